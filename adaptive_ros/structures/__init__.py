"""The controller's structures x, F and w_bar: the paper's examples' and any arm's."""

from adaptive_ros.structures.arm import ArmStructure
from adaptive_ros.structures.regressors import FlexibleJointStructure
from adaptive_ros.structures.regressors import OneLinkArmStructure
from adaptive_ros.structures.regressors import OneLinkStructure
from adaptive_ros.structures.regressors import Structure
from adaptive_ros.structures.regressors import STRUCTURES as _PAPERS
from adaptive_ros.structures.regressors import TwoLinkStructure
from adaptive_ros.structures.regressors import VanDerPolStructure

#: every built-in structure by the name a file gives (``structure: arm``)
STRUCTURES = {**_PAPERS, 'arm': ArmStructure}

__all__ = ['STRUCTURES', 'ArmStructure', 'FlexibleJointStructure', 'OneLinkArmStructure',
           'OneLinkStructure', 'Structure', 'TwoLinkStructure', 'VanDerPolStructure']
