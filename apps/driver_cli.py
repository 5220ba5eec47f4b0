"""The command line the result drivers share (apps/study.py, apps/tradeoff.py): the carneiro
executable, the process count, the run and report directories, --quick and --fresh."""
import os
import subprocess
import sys


def add_common_arguments(ap, src, default_output):
    ap.add_argument("--carneiro", default=os.path.join(src, "build", "carneiro"))
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--output", default=default_output)
    ap.add_argument("--report", default=None)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--fresh", action="store_true", help="delete --output first (no run is reused)")


def check_common_arguments(a):
    """Exit with the argument at fault; @return carneiro's version text for the report."""
    if a.jobs < 1:
        sys.exit(f"--jobs {a.jobs}: must be a positive integer")
    if not os.access(a.carneiro, os.X_OK):
        sys.exit(f"--carneiro {a.carneiro}: not an executable; build carneiro or name it")
    v = subprocess.run([a.carneiro, "--version"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    lines = v.stdout.splitlines()
    return (lines[0].split()[-1] + ", " + lines[1]) if v.returncode == 0 and len(lines) > 1 else "(unknown version)"
