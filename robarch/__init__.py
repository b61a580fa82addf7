"""robarch: task-and-motion planning for non-repetitive robotic timber assembly.

The library never prints and never imports click or rich; the ``cli`` package
turns its results and typed errors into terminal output and exit codes.
"""

__version__ = "0.1.0"
