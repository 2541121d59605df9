/* SPDX-License-Identifier: MIT */
/* tests/kernel/progs/kt_canfault.c - a faulty CAN link between two interfaces (cases/63-*.sh).
 *
 *   kt_canfault IF_A IF_B PPM SEED
 *
 * Copies every frame (classic and FD) from IF_A to IF_B and back, and with probability
 * PPM / 1e6 per frame does one of four faults, chosen evenly: drops it, sends it twice, holds it
 * back behind the next frame of the same direction (or 20 ms, whichever comes first: a
 * reorder), or flips one bit of its data (a corruption CAN's own CRC would have caught, so the
 * message CRC must). Seeded: the same SEED and traffic give the same faults. Runs until
 * SIGTERM/SIGINT, then prints one line "kt: INFO canfault ..." with the counts per fault and
 * exits 0 (1 if an interface cannot be opened). Needs only libc: it is part of the test rig,
 * not of qshade. */
#define _GNU_SOURCE
#include <errno.h>
#include <net/if.h>
#include <poll.h>
#include <signal.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>
#include <linux/can.h>
#include <linux/can/raw.h>

static volatile sig_atomic_t stop;
static void on_signal(int sig) { (void)sig, stop = 1; }

static uint64_t rng_state;
static uint32_t rnd(void) /* xorshift64*, upper half */
{
    rng_state ^= rng_state >> 12, rng_state ^= rng_state << 25, rng_state ^= rng_state >> 27;
    return (uint32_t)((rng_state * 2685821657736338717ull) >> 32);
}

static uint64_t mono_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000u + (uint64_t)ts.tv_nsec / 1000u;
}

static int open_if(const char *name)
{
    int s = socket(PF_CAN, SOCK_RAW, CAN_RAW);
    if (s < 0) return -1;
    int on = 1;
    (void)setsockopt(s, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on);
    struct sockaddr_can a;
    memset(&a, 0, sizeof a);
    a.can_family = AF_CAN;
    a.can_ifindex = (int)if_nametoindex(name);
    if (!a.can_ifindex || bind(s, (struct sockaddr *)&a, sizeof a) != 0) {
        close(s);
        return -1;
    }
    return s;
}

typedef struct {
    struct canfd_frame f;
    size_t size; /* CAN_MTU or CANFD_MTU */
    uint64_t since_us;
    bool held;
} held_frame;

static unsigned long relayed, dropped, duplicated, reordered, flipped, write_errors;

static void out(int s, const struct canfd_frame *f, size_t size)
{
    if (write(s, f, size) != (ssize_t)size) write_errors++;
}

int main(int argc, char **argv)
{
    if (argc != 5) {
        fprintf(stderr, "usage: kt_canfault IF_A IF_B PPM SEED\n");
        return 2;
    }
    const unsigned long ppm = strtoul(argv[3], NULL, 0);
    rng_state = strtoull(argv[4], NULL, 0) * 0x9E3779B97F4A7C15ull + 1u;
    int s[2] = {open_if(argv[1]), open_if(argv[2])};
    if (s[0] < 0 || s[1] < 0) {
        fprintf(stderr, "kt_canfault: cannot open %s or %s: %s\n", argv[1], argv[2], strerror(errno));
        return 1;
    }
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal; /* no SA_RESTART: poll returns EINTR */
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    held_frame hold[2];
    memset(hold, 0, sizeof hold);
    while (!stop) {
        struct pollfd p[2] = {{s[0], POLLIN, 0}, {s[1], POLLIN, 0}};
        int r = poll(p, 2, 5);
        if (r < 0 && errno != EINTR) break;
        const uint64_t now = mono_us();
        for (int d = 0; d < 2; d++) { /* d: from s[d] to s[1 - d] */
            if (hold[d].held && now - hold[d].since_us >= 20000u) {
                out(s[1 - d], &hold[d].f, hold[d].size);
                hold[d].held = false;
            }
            if (r <= 0 || !(p[d].revents & POLLIN)) continue;
            struct canfd_frame f;
            ssize_t n = read(s[d], &f, sizeof f);
            if (n != CAN_MTU && n != CANFD_MTU) continue;
            relayed++;
            int act = rnd() % 1000000u < ppm ? (int)(rnd() % 4u) + 1 : 0;
            if (act == 4 && f.len == 0) act = 0; /* nothing to flip */
            switch (act) {
            case 1: dropped++; continue;
            case 2: duplicated++; out(s[1 - d], &f, (size_t)n); break;
            case 3:
                if (!hold[d].held) {
                    reordered++;
                    hold[d].f = f, hold[d].size = (size_t)n, hold[d].since_us = now, hold[d].held = true;
                    continue;
                }
                break; /* one frame held at a time */
            case 4: flipped++; f.data[rnd() % f.len] ^= (uint8_t)(1u << (rnd() % 8u)); break;
            default: break;
            }
            out(s[1 - d], &f, (size_t)n);
            if (hold[d].held && act != 3) { /* the held frame goes out behind this one */
                out(s[1 - d], &hold[d].f, hold[d].size);
                hold[d].held = false;
            }
        }
    }
    printf("kt: INFO canfault %s<->%s p=%.4f seed %s: %lu frames, %lu dropped, %lu duplicated, %lu reordered, "
           "%lu bit-flipped, %lu write errors\n",
           argv[1], argv[2], (double)ppm / 1e6, argv[4], relayed, dropped, duplicated, reordered, flipped, write_errors);
    close(s[0]);
    close(s[1]);
    return 0;
}
