"""Command-line programs: offline runner, plots, experiment runner, re-run, benchmark."""
