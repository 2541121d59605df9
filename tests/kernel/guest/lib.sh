# SPDX-License-Identifier: MIT
# /lib/kt/lib.sh - helpers for the guest's /init and the case scripts (busybox sh).
# A case script prints result lines through kt_pass / kt_fail (or a test program prints
# "kt: PASS ..." / "kt: FAIL ..." itself) and exits non-zero if something failed.

kt_pass() { echo "kt: PASS $1"; }
kt_fail() { echo "kt: FAIL $1: $(echo "$2" | tr '\n' ' ')"; }
kt_info() { echo "kt: INFO $*"; }

# kt_check NAME COMMAND...: PASS if the command succeeds, else FAIL with its output.
kt_check() {
  _n=$1; shift
  if _o=$("$@" 2>&1); then kt_pass "$_n"; return 0; fi
  kt_fail "$_n" "$_o"; return 1
}

# kt_wait_rcv DEV N [TRIES]: wait until DEV has at least N receivers in the CAN core's
# receive lists (a background candump/isotprecv is registered only once it shows there).
# All lists count: candump without filters is in rcvlist_all, an ISO-TP socket's exact
# 11-bit id in rcvlist_sff, 29-bit ids in rcvlist_eff, masks in rcvlist_fil.
kt_wait_rcv() {
  _i=0
  while [ $_i -lt ${3:-200} ]; do
    [ "$(kt_rcv_count $1)" -ge "$2" ] && return 0
    usleep 10000; _i=$((_i + 1))
  done
  return 1
}

# kt_rcv_count DEV: receivers registered on DEV now.
kt_rcv_count() { cat /proc/net/can/rcvlist_* 2>/dev/null | grep -c "^ *$1 "; }

# Run one case script with a time limit; count its result lines; add a FAIL if it exited
# non-zero without reporting a failure, and a PASS named after it if it reported nothing.
kt_run_case() {
  _name=$1 _script=$2
  _out=/tmp/case.$_name.out
  _t0=$(cut -d' ' -f1 /proc/uptime)
  # live on the console (a hang still shows how far it got), and kept to count the results
  { timeout ${KT_CASE_TIMEOUT:-150} sh "$_script" 2>&1; echo $? >/tmp/case.rc; } | tee $_out
  _rc=$(cat /tmp/case.rc)
  _p=$(grep -c '^kt: PASS ' $_out); _f=$(grep -c '^kt: FAIL ' $_out)
  if [ $_rc -ne 0 ] && [ $_f -eq 0 ]; then
    [ $_rc -eq 143 ] && _why="timed out" || _why="exit $_rc"
    kt_fail "$_name" "$_why: $(tail -3 $_out)"
  elif [ $_p -eq 0 ] && [ $_f -eq 0 ]; then
    kt_pass "$_name"
  fi
  kt_info "case $_name: exit $_rc, $(awk -v a=$_t0 -v b=$(cut -d' ' -f1 /proc/uptime) 'BEGIN{printf "%.2f", b-a}') s"
}
