#!/usr/bin/env bash
# Usage: tools/check_interrupts.sh   (no arguments; about 10 minutes; outside make test)
# Every file the notebook runner writes must stay readable whatever the moment of the interrupt.
# Ten times, the run of reproduce/ and extensions/01-06 is interrupted at a random moment (as
# Ctrl-C does: SIGINT to its process group; every other round SIGTERM, as `kill` does), and every
# tracked output file must still be readable, with no temporary file left beside it.  A runner
# that has not stopped 60 s after the signal is killed and the round fails.  Exit status 1 when a
# round fails.
set -u
if [ $# -ne 0 ]; then
  echo "Usage: tools/check_interrupts.sh (no arguments: it interrupts tools/run_notebooks.py" \
       "ten times on reproduce/ and extensions/01-06, rewriting them in place)" >&2
  exit 2
fi
cd "$(dirname "$0")/.." || exit 2
PY=.venv/bin/python
if [ ! -x "$PY" ]; then
  echo "tools/check_interrupts.sh: $PY is missing: run make .venv/.installed first" >&2
  exit 2
fi
log=$(mktemp)
trap 'rm -f "$log"' EXIT
failed=0
for i in $(seq 1 10); do
  delay=$("$PY" -c "import random; random.seed($i); print(round(random.uniform(2, 70), 1))")
  if [ $((i % 2)) -eq 0 ]; then sig=TERM; else sig=INT; fi
  setsid "$PY" tools/run_notebooks.py reproduce/*.ipynb extensions/0[1-6]*.ipynb > "$log" 2>&1 &
  pid=$!
  sleep "$delay"
  kill -"$sig" -- -"$pid" 2>/dev/null
  for _ in $(seq 1 600); do   # at most 60 s for the runner to stop
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.1
  done
  stuck=""
  if kill -0 "$pid" 2>/dev/null; then
    kill -KILL -- -"$pid" 2>/dev/null
    stuck=" NOT STOPPED within 60 s, killed"
  fi
  wait "$pid"
  rc=$?
  sleep 1
  result=$("$PY" - <<'PY'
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
# ddmr.files.atomic_path's temporary files: ".NAME.RANDOM.tmp.SUFFIX"
tmp = sorted(str(p) for d in ("figures", "reproduce", "extensions") for p in pathlib.Path(d).rglob(".*.tmp*"))
print(f"unreadable {len(bad)} {bad[:3]} temporaries {tmp}")
PY
)
  echo "interrupt $i: SIG$sig at ${delay}s (exit $rc)$stuck: $result"
  if [ -n "$stuck" ] || [ "$result" != "unreadable 0 [] temporaries []" ]; then failed=1; fi
done
git status --short | head
exit $failed
