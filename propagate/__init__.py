"""Crack growth over an evolving reference configuration (Sendova 2008, Chapters V-VI)."""

__version__ = "0.1.0"
