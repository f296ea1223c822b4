"""Figures of the paper and beyond, in one consistent style (presentation layer)."""
