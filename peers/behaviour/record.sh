#!/usr/bin/env bash
# Record the --json output of every torvib subcommand on the bundled files and on small test models, so that
# a restructuring (issue 11) can be checked to preserve every number: run it before and after, then
#   python3 peers/behaviour/compare.py BEFORE_DIR AFTER_DIR
# Run by hand from the repository root (not part of `cargo test`): ./peers/behaviour/record.sh DIR
# Takes a few minutes (the ice, sweep, rig and report runs).
set -euo pipefail
out=${1:?usage: record.sh OUTPUT_DIR}
mkdir -p "$out"
cargo build --release --quiet
t=target/release/torvib
models=$(mktemp -d)
cat > "$models/two_inertia.toml" <<'TOML'
name = "two inertias"
[[inertia]]
name = "a"
inertia = 24000.0
damping = 2000.0
[[inertia]]
name = "b"
inertia = 1300.0
[[shaft]]
name = "s"
from = "a"
to = "b"
stiffness = 6.0e8
damping = 1.0e3
[[excitation]]
node = "a"
order = 1.0
amplitude = 1000.0
[operating]
rated_speed_rpm = 150.0
min_speed_rpm = 60.0
max_speed_rpm = 150.0
blades = 4
speed_node = "b"
TOML
cat > "$models/grounded_chain.toml" <<'TOML'
name = "grounded chain"
[[inertia]]
name = "n1"
inertia = 10.0
[[inertia]]
name = "n2"
inertia = 20.0
[[inertia]]
name = "n3"
inertia = 5.0
[[shaft]]
name = "k0"
from = "ground"
to = "n1"
stiffness = 1.0e6
[[shaft]]
name = "k1"
from = "n1"
to = "n2"
stiffness = 2.0e6
damping = 50.0
[[coupling]]
name = "c"
kind = "linear"
from = "n2"
to = "n3"
stiffness = 5.0e5
damping = 100.0
TOML

run() { # name, args...
  local name=$1; shift
  echo "torvib $*" >&2
  "$t" "$@" --json > "$out/$name.json" || echo "  (exit $?)" >&2
}
for m in data/reference_drive_train.toml "$models/two_inertia.toml" "$models/grounded_chain.toml"; do
  b=$(basename "$m" .toml)
  run "modes_$b" modes "$m"
  run "campbell_$b" campbell "$m" --steps 41
done
run margin_reference margin
run margin_two_inertia margin "$models/two_inertia.toml"
run response_reference response --input engine --output shaft.to --points 400 --log
run response_chain response "$models/grounded_chain.toml" --input n1 --output c --points 200
run forced_reference forced
run forced_two_inertia forced "$models/two_inertia.toml" --steps 51
run beam beam --length 0.3 --height 0.0605 --width 0.06 --youngs-modulus 2.1e11 --density 7850 --modes 4
run catalogue catalogue
run catalogue_thesis catalogue data/bc_110_10_45_thesis.toml
run coupling coupling
run coupling_thesis coupling data/bc_110_10_45_thesis.toml
run rig rig
run ice ice
run ice_linear ice --coupling linear
run ice_sweep ice-sweep --cases 1,2,3,4
"$t" report --out "$out/report" --quiet > /dev/null && cp "$out/report/report.json" "$out/report.json"
rm -rf "$models"
echo "recorded in $out" >&2
