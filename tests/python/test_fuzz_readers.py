"""oqtools' readers under hypothesis (fuzz_readers.py), briefly: a fixed-seed run of each
target's property, so that a regression of a fixed bug shows in the suite. The long runs are
scripts/fuzz.sh summarize|perf-track SECONDS."""
import pytest

import fuzz_readers


@pytest.mark.parametrize("target", sorted(fuzz_readers.TARGETS))
def test_reader_survives_mutated_inputs(target):
    fuzz_readers.property_for(target, examples=150)()


def test_the_mutations_reach_past_the_header():
    # A property that holds only because every input fails at once would test nothing: some
    # mutated runs must summarize (exit 0) and some must be refused (exit 2).
    import hypothesis.strategies as st
    from hypothesis import given, settings
    outcomes = set()
    original = fuzz_readers.expect_clean

    def record(name, run):
        status = []
        original(name, lambda: status.append(run()) or status[-1])
        outcomes.add(status[-1])
    fuzz_readers.expect_clean = record
    try:
        settings(max_examples=120, database=None, deadline=None, derandomize=True)(
            given(st.data())(fuzz_readers.summarize_case))()
    finally:
        fuzz_readers.expect_clean = original
    assert outcomes == {0, 2}
