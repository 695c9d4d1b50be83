"""Scores: extraction against toy ground truth (later: module metrics, Table 1 metrics)."""

from .extraction import ExtractionScore, score_extraction
