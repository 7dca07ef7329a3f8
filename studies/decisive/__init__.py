"""The decisive study (see its README.md)."""
