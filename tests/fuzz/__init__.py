"""Fuzzing helpers of the test suite (``tests/fuzz/mutate.py``: the mutation fuzzer)."""
