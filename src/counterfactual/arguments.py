"""Command-line parsing whose errors keep the project's contract: one line `error: ...` on
stderr, nothing on stdout, exit code 2 (argparse itself prints its usage first)."""

from __future__ import annotations

import argparse
import sys
from typing import NoReturn

EXIT_INVALID_INPUT = 2


class OneLineParser(argparse.ArgumentParser):
    """An ArgumentParser whose errors (an unknown option, a value of the wrong type) are one
    line on stderr naming the program, and exit code 2; --help is unchanged."""

    def error(self, message: str) -> NoReturn:
        """Prints `error: prog: message` on stderr and exits with code 2."""
        text = " ".join(message.split())
        sys.stderr.write(f"error: {self.prog}: {text}\n")
        raise SystemExit(EXIT_INVALID_INPUT)
