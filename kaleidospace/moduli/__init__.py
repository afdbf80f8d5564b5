"""What the space is: the system (eq:DH), its evaluators, configurations, gauge and exports."""

from ..lazy import lazy_attributes
from .configuration import Configuration
from .curve import darboux_curve
from .degeneracy import Degeneracy, degeneracy
from .equations import KaleidocycleEquations
from .gauge import from_gauge, to_gauge
from .validation import check_c, check_hinges, check_n, check_orientation

# the symbolic system (sympy) and the linkages (sympy, networkx) are imported on first use
__getattr__, __dir__ = lazy_attributes(__name__, {
    "HingedNetwork": ".linkage", "network_from_dict": ".linkage_io",
    "PinJointLinkage": ".pin_joint", "KaleidocycleSystem": ".system"}, globals())

__all__ = [
    "Configuration", "KaleidocycleEquations", "KaleidocycleSystem", "darboux_curve",
    "from_gauge", "to_gauge", "check_c", "check_hinges", "check_n", "check_orientation",
    "HingedNetwork", "PinJointLinkage", "network_from_dict", "Degeneracy", "degeneracy",
]
