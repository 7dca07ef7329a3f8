"""The paper study (see its README.md)."""
