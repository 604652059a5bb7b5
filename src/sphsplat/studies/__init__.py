"""Studies: sets of runs of the same scene that answer one question, with a report."""
