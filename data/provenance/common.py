"""What every workbook module of ``data/provenance`` shares: its folder, the path to ``sass``,
and the source key of a labelled modelling choice.

Importing this module puts the repository root on ``sys.path``, so that the builders import
``sass`` when run from a checkout; the workbook modules import it before ``sass``.
"""

from __future__ import annotations

import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
if str(HERE.parents[1]) not in sys.path:
    sys.path.insert(0, str(HERE.parents[1]))

#: the source key of a value chosen by us; its row's note gives the reason
MC = "modelling_choice"
