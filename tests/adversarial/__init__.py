"""The standing adversarial suite (see conftest.py)."""
