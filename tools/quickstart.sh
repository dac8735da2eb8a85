#!/usr/bin/env bash
# Quick start: set up, build, and run the default deck. Prints where its output is.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
echo "== running decks/quickstart.deck"
./build/bin/adaptsph run decks/quickstart.deck   # writes quickstart-output/
echo
echo "Output: $(pwd)/quickstart-output/picture.png    (the von Mises field: open it in any image viewer)"
echo "        $(pwd)/quickstart-output/particles.pvd  (open it in ParaView)"
