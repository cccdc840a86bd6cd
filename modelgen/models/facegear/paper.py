"""The seed paper's Sect. 3 claims that name a speed: what, where, and on which case its figure
shows it. Kept as data so that the Campbell diagram marks them and `reproduce` tests each on its
case; where the paper's text and its caption name different cases, both are listed."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class ClaimedSpeed:
    rpm: float
    what: str
    figure: str
    cases: tuple[object, ...]  # the case(s) its figure or text names
    torque: float = 600.0


CLAIMED_SPEEDS = (
    ClaimedSpeed(2500.0, "light load periodic below", "Fig 6", ("unmodified",), 10.0),
    ClaimedSpeed(
        3000.0, "resonance with the first mode, periodic and chaotic", "Figs 6, 8", ("unmodified",), 10.0
    ),
    ClaimedSpeed(6000.0, "light load chaotic above, heavy load periodic above", "Figs 6, 7", ("unmodified",)),
    ClaimedSpeed(5631.0, "jump window opens (single-sided impact)", "Fig 13", (2,)),
    ClaimedSpeed(5701.0, "jump window closes", "Fig 13", (2,)),
    ClaimedSpeed(5651.0, "two coexisting period-1 solutions", "Fig 14(1)", (2,)),
    ClaimedSpeed(5781.0, "coexisting period-2 and period-1", "Fig 14(2)", (2,)),
    ClaimedSpeed(6585.0, "coexisting period-1 and period-3, double-sided impact", "Fig 14(3)", (2,)),
    # Sect. 3.3 says case 2; Fig 15 is captioned an enlargement of Fig 7, the unmodified drive
    ClaimedSpeed(5762.0, "first period doubling, then chaos", "Fig 15", ("unmodified", 2)),
    ClaimedSpeed(6545.0, "period-1 to period-3 (down sweep), then chaos", "Fig 15", ("unmodified", 2)),
    ClaimedSpeed(6947.0, "period doubling, no chaos", "Fig 15", ("unmodified", 2)),
    ClaimedSpeed(7068.0, "period doubling, no chaos", "Fig 15", ("unmodified", 2)),
    ClaimedSpeed(6033.0, "sudden onset of chaos", "Fig 15", ("unmodified", 2)),
    ClaimedSpeed(6143.0, "sudden onset of chaos", "Fig 15", ("unmodified", 2)),
)
