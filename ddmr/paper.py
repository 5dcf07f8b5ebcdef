"""The numbers and shapes Sec. V quotes, typed once (the thing under test).

Each quote is typed as the paper prints it (`printed`); its value is derived from that text.
Fields:

  printed   the number as Sec. V prints it
  unit      its unit (the paper gives units for the torques and errors only; E39)
  key       the key of ddmr.summary.key_numbers() it is compared with
  read      how the paper obtained it: "number" (a value from the simulation, printed with its
            digits), "plot" (a level read off a figure: the torque "from 0"), "time" (a
            convergence time read off a figure, with no criterion: E40)
  signed    False where the paper prints a size without a sign (the orientation error "1 rad",
            beside signed position errors); then only the magnitude is compared
  figure    the figure of the text it describes (the text's numbering, E18)
  time      for a value at a given instant: that instant (s)
  source    where in Sec. V it is quoted (paraphrased: the paper's sentences are not copied)

SHAPES are what Sec. V says of the curves around the quoted torques, checked beside the numbers.
"""
from __future__ import annotations

import decimal

__all__ = ["PAPER_QUOTES", "SHAPES", "QUOTE_TITLES", "printed_value", "figure_scale"]

#: Every number Sec. V quotes, typed once as printed: {quote: its value, unit, key, how read}.
PAPER_QUOTES = {
    "pose_agreement_time": dict(
        printed="1.8", unit="s", key="settle_time", read="time", figure=4,
        source="Sec. V, fourth paragraph (Fig. 4): position and orientation agree with the "
               "reference within 1.8 s"),
    "error_convergence_time": dict(
        printed="2", unit="s", key="settle_time", read="time", figure=9,
        source="Sec. V, last paragraph (Fig. 9): the tracking errors reach zero after 2 s"),
    "max_x_error": dict(
        printed="-0.097", unit="m", key="extreme_x_e", read="number", figure=9,
        source="Sec. V, last paragraph (Fig. 9): largest position error, x component, -0.097 m"),
    "max_y_error": dict(
        printed="-0.278", unit="m", key="extreme_y_e", read="number", figure=9,
        source="Sec. V, last paragraph (Fig. 9): largest position error, y component, -0.278 m"),
    "max_phi_error": dict(
        printed="1", unit="rad", key="extreme_phi_e", read="number", figure=9, signed=False,
        source="Sec. V, last paragraph (Fig. 9): largest orientation error, 1 rad (no sign)"),
    "tau_R_start": dict(
        printed="0", unit="N m", key="tau_R_0", read="plot", figure=8, time=0.0,
        source="Sec. V, fifth paragraph (Fig. 8): the right torque starts from 0"),
    "tau_R_after_0p1": dict(
        printed="2.116", unit="N m", key="tau_R_0p1", read="number", figure=8, time=0.1,
        source="Sec. V, fifth paragraph (Fig. 8): the right torque reaches 2.116 N m at 0.1 s"),
    "tau_L_start": dict(
        printed="6.726", unit="N m", key="tau_L_0", read="number", figure=8, time=0.0,
        source="Sec. V, fifth paragraph (Fig. 8): the left torque falls from 6.726 N m at the start"),
}

#: The shapes Sec. V describes (fifth paragraph, Fig. 8); the peak time is printed as "0.1".
SHAPES = {
    "tau_R_rises_to_peak": dict(
        signal="tau_R", printed_time="0.1",
        source="Sec. V, fifth paragraph (Fig. 8): the right torque rises from 0 to its peak in "
               "0.1 s, then falls back"),
    "tau_L_falls_from_start": dict(
        signal="tau_L",
        source="Sec. V, fifth paragraph (Fig. 8): the left torque falls sharply from its start"),
}

#: Row titles of the comparison tables.
QUOTE_TITLES = {
    "pose_agreement_time": "pose agrees with the reference (Fig. 4)",
    "error_convergence_time": "tracking errors converge (Fig. 9)",
    "max_x_error": "maximum x error (Fig. 9)",
    "max_y_error": "maximum y error (Fig. 9)",
    "max_phi_error": "maximum orientation error (Fig. 9)",
    "tau_R_start": "right torque at the start (Fig. 8)",
    "tau_R_after_0p1": "right torque at 0.1 s (Fig. 8)",
    "tau_L_start": "left torque at the start (Fig. 8)",
    "tau_R_rises_to_peak": "right torque rises to a peak at 0.1 s (Fig. 8)",
    "tau_L_falls_from_start": "left torque falls from its start (Fig. 8)",
}


def printed_value(text):
    """The number a printed quote denotes ("-0.097" -> -0.097)."""
    return float(decimal.Decimal(text))


for _quote in PAPER_QUOTES.values():
    _quote["value"] = printed_value(_quote["printed"])
    _quote.setdefault("signed", True)
    _quote.setdefault("time", None)
SHAPES["tau_R_rises_to_peak"]["peak_time"] = printed_value(SHAPES["tau_R_rises_to_peak"]["printed_time"])
del _quote


def figure_scale(figure):
    """The scale of one of the paper's figures, from what Sec. V quotes on it: the largest quoted
    magnitude (Fig. 8: 6.726 N m).  A level read off that figure is judged against this scale."""
    values = [abs(q["value"]) for q in PAPER_QUOTES.values() if q["figure"] == figure and q["read"] != "time"]
    if not values or max(values) == 0:
        raise ValueError(f"Sec. V quotes no non-zero level on Fig. {figure}")
    return max(values)
