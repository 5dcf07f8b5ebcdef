#!/usr/bin/env bash
# Usage: tools/check_interrupts.sh   (about 10 minutes; outside make test). Issue 14: every file the
# notebook runner writes must stay readable whatever the moment of the Ctrl-C.
# Interrupt the notebook run (as Ctrl-C does: SIGINT to the process group) at random moments and
# check that every tracked output file is still readable and no temporary file is left.
cd "$(dirname "$0")/.."
for i in $(seq 1 10); do
  delay=$(python3 -c "import random; random.seed($i); print(round(random.uniform(2, 70), 1))")
  setsid .venv/bin/python tools/run_notebooks.py reproduce/*.ipynb extensions/0[1-6]*.ipynb > /tmp/int_run.log 2>&1 &
  pid=$!
  sleep "$delay"
  kill -INT -- -"$pid" 2>/dev/null
  wait "$pid"
  rc=$?
  sleep 1
  result=$(.venv/bin/python - <<'PY'
import json, pathlib, subprocess, xml.dom.minidom
import nbformat
from PIL import Image
bad = []
for name in subprocess.run(["git", "ls-files", "figures", "reproduce", "extensions"], capture_output=True, text=True).stdout.split():
    p = pathlib.Path(name)
    try:
        if p.suffix == ".svg": xml.dom.minidom.parse(str(p))
        elif p.suffix == ".png": Image.open(p).verify()
        elif p.suffix == ".json": json.loads(p.read_text())
        elif p.suffix == ".ipynb": nbformat.validate(nbformat.read(p, as_version=4))
        elif p.suffix == ".gif": Image.open(p).verify()
    except Exception as e:
        bad.append(f"{name}: {type(e).__name__}")
tmp = [str(p) for d in ("figures", "reproduce", "extensions") for p in pathlib.Path(d).glob(".*.tmp")]
print(f"unreadable {len(bad)} {bad[:3]} temporaries {tmp}")
PY
)
  echo "interrupt $i at ${delay}s (exit $rc): $result"
done
git status --short | head
