"""Plots shared by the command-line tools, the study report and the bag tools (matplotlib)."""
