"""The ``robarch`` command line (click + rich). Only this package talks to the terminal."""
