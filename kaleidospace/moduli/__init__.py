"""What the space is: the system (eq:DH), its evaluators, configurations, gauge and exports."""

from .configuration import Configuration
from .curve import darboux_curve
from .equations import KaleidocycleEquations
from .gauge import from_gauge, procrustes_distance, to_gauge
from .linkage import HingedNetwork, PinJointLinkage
from .mobility import mobility
from .system import KaleidocycleSystem
from .validation import check_c, check_hinges, check_n, check_orientation

__all__ = [
    "Configuration", "KaleidocycleEquations", "KaleidocycleSystem", "darboux_curve",
    "from_gauge", "to_gauge", "procrustes_distance", "check_c", "check_hinges", "check_n",
    "check_orientation", "HingedNetwork", "PinJointLinkage", "mobility",
]
