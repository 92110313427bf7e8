"""Regressor structures F and w_bar of the paper's examples (the controller's side)."""

from adaptive_ros.structures.regressors import (
    STRUCTURES, FlexibleJointStructure, OneLinkStructure, Structure, VanDerPolStructure)

__all__ = ['STRUCTURES', 'FlexibleJointStructure', 'OneLinkStructure', 'Structure',
           'VanDerPolStructure']
