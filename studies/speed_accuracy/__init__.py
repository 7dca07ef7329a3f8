"""The speed accuracy study (see its README.md)."""
