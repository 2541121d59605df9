/* SPDX-License-Identifier: MIT */
/* sim/keyfile.h - the host's secrets for authenticated CAN messages (docs/protocol-auth.md):
 * the AES-128 key file (qshade-node --key-file, qshade-can send --key-file, keygen) and a
 * node's persisted freshness floor (section 4 there: the value a restarted node starts from).
 * POSIX and libc only.
 *
 * Key file: text, one line of exactly 32 hex digits (either case) = the 16 key bytes in order;
 * spaces, tabs and CRs around that line's digits, blank lines and lines whose first non-blank
 * character is '#' (comments) anywhere; nothing else (no NUL byte, no second key line, no
 * comment after the digits). At most QSIM_KEY_FILE_MAX_BYTES bytes. Example:
 *   # node 5 (qshade-can keygen)
 *   2b7e151628aed2a6abf7158809cf4f3c
 * The key is secret. qsim_key_load checks the opened descriptor (fstat; O_NOFOLLOW, so no
 * swap between check and read) and refuses: anything but a regular file (a symbolic link, a
 * directory, a FIFO...); any permission bit for others or write for the group (mode & 0027:
 * 0600, 0640, 0400 pass; 0644, 0604, 0620, 0660 do not); an owner other than the effective
 * uid or root; over QSIM_KEY_FILE_MAX_BYTES; bad format; the all-zero key. No message quotes
 * the file's content. Expand the bytes with qs_cmac_key_init, then qsim_wipe them.
 *
 * Freshness file: the floor in decimal (1..20 digits, no sign, no leading zero but "0" itself,
 * at most UINT64_MAX) and one '\n'; nothing else. Written atomically (a temporary file
 * renamed over the old one) so a crash leaves the old or the new value, never a mix. One
 * writer per path: PATH.tmp is that writer's temporary file. Whoever can write the floor can
 * lower it (old messages acceptable again), so qsim_fresh_load refuses, as for a key, a file
 * of another owner, a link or no regular file, and one writable by group or others (mode &
 * 0022); reading is allowed (the floor is no secret).
 *
 * Errors: -1 and one line in err (err may be NULL; cut to errlen bytes) naming the path and
 * the reason, e.g. "key file /etc/qshade/node5.key is readable by others (mode 0644): chmod
 * 600 /etc/qshade/node5.key". */
#ifndef QSIM_KEYFILE_H
#define QSIM_KEYFILE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "qshade/cmac.h"

#define QSIM_KEY_FILE_MAX_BYTES 4096u  /* largest key file read (room for comment lines) */
#define QSIM_FRESH_FILE_MAX_BYTES 21u  /* 20 digits of UINT64_MAX and the newline */

/* key[0..15] := the key file at path (format and refusals above). -1: key zeroed, err set. */
int qsim_key_load(const char *path, uint8_t key[QS_AES128_KEY_BYTES], char *err, size_t errlen);

/* Create path, mode 0600, as 32 lowercase hex digits and '\n', file and directory synced;
 * never replaces a file or follows a link. -1 (nothing left): the all-zero key, any failure. */
int qsim_key_write(const char *path, const uint8_t key[QS_AES128_KEY_BYTES], char *err,
                   size_t errlen);

/* 0, *floor := the value stored at path, *exists = true; no such file: 0, *floor = 0, *exists
 * = false. -1 (*floor = 0, *exists = false): bad content or a file refused as above. */
int qsim_fresh_load(const char *path, uint64_t *floor, bool *exists, char *err, size_t errlen);

/* path := value: PATH.tmp (0600, a stale one removed first) written, synced, renamed over path,
 * the directory synced. -1: any failure (before the rename: old file kept, PATH.tmp removed). */
int qsim_fresh_store(const char *path, uint64_t value, char *err, size_t errlen);

/* Zero n_bytes at p with volatile stores the compiler must keep (key material); NULL ignored. */
void qsim_wipe(void *p, size_t n_bytes);

#endif
