#!/bin/sh
# rotordyn hb beside NLvib (GNU Octave) on NLvib's examples 01 (Duffing, H = 7, Ω 0.5 → 1.6)
# and 02 (two-DOF chain with cubic springs, H = 7, Ω 0.8 → 1.4): same equations, same H.
# NLvib lives in ../shared/peers/NLvib (override with NLVIB=...); Octave:
#   apt-get install -y --no-install-recommends octave
# Run from the repository root or from here:  sh bench/nlvib/run.sh  (SKIP_TIGHT=1: compare
# with NLvib's default-tolerance branches instead of the tight ones, no 10-minute Octave run)
set -e
cd "$(dirname "$0")"
ROOT=$(cd ../.. && pwd)
cargo build --release --manifest-path "$ROOT/Cargo.toml" -p rotordyn --example bench_nlvib -q && cargo build --release --manifest-path "$ROOT/Cargo.toml" -p rotordyn-cli -q
BIN="$ROOT/target/release/rotordyn"
EX="$ROOT/target/release/examples/bench_nlvib"

echo "== NLvib (Octave), its default fsolve tolerances: the timing =="
octave-cli --no-gui nlvib_duffing.m 2>/dev/null | grep '^NLvib'
octave-cli --no-gui nlvib_two_dof.m 2>/dev/null | grep '^NLvib'
if [ -z "$SKIP_TIGHT" ]; then
  echo "== NLvib with fsolve to 1e-14: the branches of the agreement check (the Duffing one takes ~10 min) =="
  NLVIB_TIGHT=1 octave-cli --no-gui nlvib_duffing.m 2>/dev/null | grep '^NLvib'
  NLVIB_TIGHT=1 octave-cli --no-gui nlvib_two_dof.m 2>/dev/null | grep '^NLvib'
  TIGHT=_tight
fi

echo "== rotordyn hb (the command, wall time of the whole process, best of 5) =="
best() {
  b=999
  for i in 1 2 3 4 5; do
    s=$(date +%s.%N); "$@" > /dev/null; e=$(date +%s.%N)
    b=$(echo "$e - $s" | bc -l | awk -v b="$b" '{ print ($1 < b) ? $1 : b }')
  done
  echo "$b"
}
echo "duffing, Hill stability: $(best "$BIN" hb duffing.toml --speeds 0.5rad/s:1.6rad/s:20 --harmonics 7 --force 0:x:0.18 --json) s"
echo "duffing, no stability:   $(best "$BIN" hb duffing.toml --speeds 0.5rad/s:1.6rad/s:20 --harmonics 7 --force 0:x:0.18 --json --no-stability) s"
echo "two-DOF, Hill stability: $(best "$BIN" hb two_dof.toml --speeds 0.8rad/s:1.4rad/s:30 --harmonics 7 --force 0:x:0.11 --json) s"
echo "two-DOF, no stability:   $(best "$BIN" hb two_dof.toml --speeds 0.8rad/s:1.4rad/s:30 --harmonics 7 --force 0:x:0.11 --json --no-stability) s"

echo "== agreement with NLvib's points, and the library's time =="
echo "-- duffing"
"$EX" duffing.toml nlvib_duffing$TIGHT.csv 0.5 1.6 7 0.18 20
echo "-- two-DOF"
"$EX" two_dof.toml nlvib_two_dof$TIGHT.csv 0.8 1.4 7 0.11 30
