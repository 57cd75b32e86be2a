#!/bin/sh
# Fits the built-in robots' collision pieces to their real visual meshes (the vendors'
# CAD shapes) and writes them into assets/robots/<model>/collision/ with fit.json.
# Run from the repository root with ../shared present:  sh assets/robots/fit.sh
# then: python3 assets/robots/generate.py   (the URDFs list the pieces of fit.json)
set -eu
S=../shared/robots
TAKT=${TAKT:-target/release/takt}
# The built-in URDFs are written from the fits by generate.py (boxes as <collision>).
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# FANUC's own description (Apache-2.0): its chain has two end links, so name the flange.
printf '{"urdf": "%s", "tip": "fanuc_flange"}\n' "$(realpath $S/fanuc_r2000ic_165f/fanuc_official/r2000ic_165f.urdf)" > "$tmp/fanuc.robot.json"
"$TAKT" fit-collision "$tmp/fanuc.robot.json" --from-visual --out assets/robots/fanuc-r2000ic-165f
# ROS-Industrial's ABB IRB 2400 (Apache-2.0). Its link_2 visual lacks the parallel rod
# behind the lower arm that the package's link_2_whole collision hull covers: fit both.
"$TAKT" fit-collision $S/abb_irb2400/irb2400.urdf --from-visual --add-collision link_2 --boxes 42 --out assets/robots/abb-irb2400-10
