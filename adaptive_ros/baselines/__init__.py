"""
Controllers a robot engineer would use instead of the paper's law, beside it (not inside it).

Each has the interface of :class:`adaptive_ros.core.controller.AdaptiveController` (``step``,
``structure``, ``law``, the effort limit and anti-windup), so the offline runner, the
supervisor, campaigns and the tuner run it unchanged. Chosen by ``controller:`` in the
controller's section, its gains under ``gains.``. Computed torque on the nominal model is
the paper's law frozen at its nominal start (``start_frozen: true``), so it has no class here.
"""

from adaptive_ros.baselines.base import Baseline
from adaptive_ros.baselines.pid import PID
from adaptive_ros.baselines.slotine_li import SlotineLi

#: every built-in baseline by the name a file gives (``controller: pid``)
BASELINES = {'pid': PID, 'slotine_li': SlotineLi}

__all__ = ['BASELINES', 'Baseline', 'PID', 'SlotineLi']
