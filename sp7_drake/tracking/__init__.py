"""Evaluation of tracking data against a reference (SP7 thesis, chapter 4): errors, statistics, hypothesis tests, loss of tracking."""
