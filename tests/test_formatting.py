"""ddmr.formatting: printed numbers do not depend on the last bits (ties get one more figure),
and bad input is refused."""
import pytest

from ddmr import formatting
from ddmr.formatting import TIE_TOLERANCE, format_significant, round_significant


@pytest.mark.parametrize("tie, text", [(7.6825, "7.6825"), (2.9675, "2.9675"), (-0.012345, "-0.012345"),
                                       (1234.5, "1234.5")])
def test_an_exact_tie_prints_the_same_whichever_way_its_last_bits_fall(tie, text):
    # The equal-headings start of reproduce/03 gives tau(0) = (7.6825, 2.9675) N m exactly; a CPU
    # printed 7.682 from 7.682499999999999 and another 7.683 from 7.682500000000001.
    for value in (tie * (1 - 1e-13), tie, tie * (1 + 1e-13)):
        assert format_significant(value) == text
        assert round_significant(value, 4) == float(text)


def test_values_away_from_a_tie_keep_their_figures():
    assert format_significant(7.6826) == "7.683" and format_significant(7.6824) == "7.682"
    assert format_significant(7.6825 * (1 + 100 * TIE_TOLERANCE)) == "7.683"
    assert format_significant(1.616) == "1.616" and format_significant(2.0) == "2.000"


def test_format_significant_needs_a_digit():
    with pytest.raises(ValueError, match="digits"):
        format_significant(1.0, 0)


def test_stable_decimals():
    """The decimals at which every number within the spread prints the same."""
    assert formatting.stable_decimals([0.3871, 0.3874], 0.0003) == 2      # 0.3868..0.3877: "0.39"
    assert formatting.stable_decimals([0.3871, 0.3874], 0.004) == 1       # "0.38" or "0.39"
    assert formatting.stable_decimals([0.44499, 0.44500], 2e-6) == 4      # "0.4450"
    assert formatting.stable_decimals([1.2], 0.0) == 6
    assert formatting.stable_decimals([0.4, 0.6], 0.0) is None            # "0" vs "1"
    with pytest.raises(ValueError, match="spread"):
        formatting.stable_decimals([1.0], -1.0)
