"""Shared fixtures of the studies' tests: the repository root."""
from __future__ import annotations

import os

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


@pytest.fixture
def root() -> str:
    return ROOT
