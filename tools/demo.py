"""The demo's single entry point (run by tools/demo.sh).

For now the demo runs a sample program in the terminal interpreter:

    python -m script_addon samples/hello.s

Change DEMO (or this file) to change what `bash tools/demo.sh` shows.
Extra command-line arguments are passed to the interpreter.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

#: The interpreter's arguments for the demo, relative to the repository root.
DEMO = ["samples/hello.s"]


def main(argv: list[str]) -> int:
    program = ROOT / DEMO[0]
    if not program.is_file():
        print(f"demo: error: {program.relative_to(ROOT)} not found", file=sys.stderr)
        return 1
    cmd = [sys.executable, "-m", "script_addon", *DEMO, *argv]
    print("demo: " + " ".join(["python", *cmd[1:]]), flush=True)
    return subprocess.run(cmd, cwd=ROOT).returncode


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
