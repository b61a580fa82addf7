"""Layer 4: geometry — robot model, kinematics, tools, scene, collision, motions, pictures.

Units: millimetres and radians throughout (URDF metres are scaled on load).
See docs/geometry.md for the interfaces.
"""

from robarch.geometry.collision import Attached, CollisionChecker, Hit, attach_beam, attach_tool, obb_overlap
from robarch.geometry.kinematics import IKSolutions, Kinematics, nearest_equivalent
from robarch.geometry.robot import LinkShape, RobotModel, builtin_robot, load_robot, robot_for_design
from robarch.geometry.scene import ClampPlacement, Scene, SceneObject, Workcell, beam_pose, joint_frame
from robarch.geometry.tools import Box, Grasp, ToolModel, default_tool_models, grasp_poses

__all__ = [
    "Attached", "Box", "ClampPlacement", "CollisionChecker", "Grasp", "Hit", "IKSolutions", "Kinematics",
    "LinkShape", "RobotModel", "Scene", "SceneObject", "ToolModel", "Workcell", "attach_beam", "attach_tool",
    "beam_pose", "builtin_robot", "default_tool_models", "grasp_poses", "joint_frame", "load_robot",
    "nearest_equivalent", "obb_overlap", "robot_for_design",
]
