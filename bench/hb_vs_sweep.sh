#!/bin/sh
# HB continuation against the brute-force speed sweep of the same range on the same rotor
# (examples/sfd_rotor.toml: an FE shaft on a bearing and a π-film SFD with centring spring,
# unbalance 2e-4 kg·m at the disk, gravity; 1000–9000 rpm, through the SFD's jump), each with
# RAYON_NUM_THREADS=1 and 2. Prints wall and CPU seconds and the ratios (docs/benchmarks.md).
#
#   sh bench/hb_vs_sweep.sh [SPEEDS]      # SPEEDS: sweep speeds (default 8)
#
# The sweep integrates each speed past its transient (200 revolutions) and samples 64 (the
# defaults), without the Lyapunov exponent; --chunk 4 so that two threads have two chunks
# per 8 speeds. The HB branch is continued through both folds (H = 8, stability by Hill).
set -e
cd "$(dirname "$0")/.."
BIN=${BIN:-target/release/rotordyn}
N=${1:-8}
M=examples/sfd_rotor.toml
EXC="--unbalance 3:2e-4:30 --gravity"
OUT=$(mktemp -d)
run() { # label threads command...
    label=$1; t=$2; shift 2
    RAYON_NUM_THREADS=$t /usr/bin/time -f "%e %U %S" -o "$OUT/time" "$@" > "$OUT/$label.$t.json"
    read -r wall user sys < "$OUT/time"
    cpu=$(echo "$user + $sys" | bc -l)
    echo "$label threads=$t wall_s=$wall cpu_s=$cpu"
    eval "${label}_wall_$t=$wall"
}
echo "load before: $(cut -d' ' -f1-3 /proc/loadavg)"
for t in 1 2; do
    run hb "$t" "$BIN" hb "$M" --speeds 1000:9000rpm:50 $EXC --harmonics 8 --json
    run sweep "$t" "$BIN" sweep "$M" --speeds "1000:9000rpm:$N" $EXC --no-lyapunov --chunk 4 --json
done
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
pts=$(python3 -c "import json,sys; print(len(json.load(open('$OUT/hb.1.json'))['points']))")
echo "hb points: $pts; sweep speeds: $N"
echo "sweep/hb wall (1 thread): $(echo "$sweep_wall_1 / $hb_wall_1" | bc -l | cut -c1-6)"
echo "sweep/hb wall (2 threads): $(echo "$sweep_wall_2 / $hb_wall_2" | bc -l | cut -c1-6)"
echo "per point, sweep/hb (1 thread): $(echo "($sweep_wall_1 / $N) / ($hb_wall_1 / $pts)" | bc -l | cut -c1-6)"
echo "thread scaling 1→2: hb $(echo "$hb_wall_1 / $hb_wall_2" | bc -l | cut -c1-5)×, sweep $(echo "$sweep_wall_1 / $sweep_wall_2" | bc -l | cut -c1-5)×"
rm -rf "$OUT"
