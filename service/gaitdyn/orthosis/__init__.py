"""Orthosis servomotor torque specification on the 7-member biped (Farrell's method and a dynamic method)."""

from .farrell import FarrellOptions, FarrellResult, run_farrell
from .kinematics import ClinicalKinematics, winter_stride
from .specification import JointSpec, MotorCheck, MotorData, SpringFit
from .specify import JOINTS, METHODS, JointResult, TorqueSpecification, specify_torque

__all__ = ["FarrellOptions", "FarrellResult", "run_farrell", "ClinicalKinematics", "winter_stride", "JointSpec",
           "MotorCheck", "MotorData", "SpringFit", "JOINTS", "METHODS", "JointResult", "TorqueSpecification",
           "specify_torque"]
