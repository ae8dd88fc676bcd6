#!/usr/bin/env python3
"""Runs the figure scripts of this folder for fgc (cli::RunPython), one or many per process.

usage: render_all.py [--figure-format FMT[,FMT...]] SCRIPT.py ARGS...
                    one figure, as `python3 SCRIPT.py ARGS...` would
       render_all.py --serve             figures on request (fgc demo: one process for all)

--figure-format png|pdf|svg (or a comma list; default png) writes each figure FOO.png as
FOO.<format> for each listed format ($FGC_FIGURE_FORMAT for the script's fgc_style.save()).

--serve reads one JSON job per line on stdin, {"script": PATH, "args": [...]}, runs the script
as __main__ with those arguments (and "figure_format": "pdf,svg" when given) and answers on file descriptor 3 with one JSON line,
{"status": EXIT_STATUS, "output": WHAT_IT_PRINTED}. Python, matplotlib and the fonts are
loaded once instead of once per figure. The scripts stay plain programs: each run gets a
fresh module namespace, and every figure left open is closed after it.
"""
import contextlib
import io
import json
import os
import runpy
import sys
import traceback


def run_script(script, args, figure_format=None):
    if figure_format is not None:
        os.environ["FGC_FIGURE_FORMAT"] = figure_format
    sys.argv = [script] + list(args)
    runpy.run_path(script, run_name="__main__")


def serve():
    answers = os.fdopen(3, "w")
    for line in sys.stdin:
        if not line.strip():
            continue
        job = json.loads(line)
        output = io.StringIO()
        status = 0
        with contextlib.redirect_stdout(output), contextlib.redirect_stderr(output):
            try:
                run_script(job["script"], job["args"], job.get("figure_format", "png"))
            except SystemExit as e:  # what the interpreter would make of it
                if e.code is None or isinstance(e.code, int):
                    status = e.code or 0
                else:
                    print(e.code, file=sys.stderr)
                    status = 1
            except Exception:  # noqa: BLE001 -- reported like an uncaught exception
                traceback.print_exc()
                status = 1
        if "matplotlib.pyplot" in sys.modules:
            sys.modules["matplotlib.pyplot"].close("all")
        answers.write(json.dumps({"status": status, "output": output.getvalue()}) + "\n")
        answers.flush()


def main():
    if len(sys.argv) >= 2 and sys.argv[1] == "--serve":
        serve()
    elif len(sys.argv) >= 4 and sys.argv[1] == "--figure-format":
        run_script(sys.argv[3], sys.argv[4:], sys.argv[2])
    elif len(sys.argv) >= 2:
        run_script(sys.argv[1], sys.argv[2:])
    else:
        sys.exit(__doc__)


if __name__ == "__main__":
    main()
