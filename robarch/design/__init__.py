"""Layer 1: the design file (schema, model, validation)."""

from robarch.design.load import build_design, load_design, schema
from robarch.design.model import Beam, Design, Frame, Joint, Robot, Tool, ToolType

__all__ = ["Beam", "Design", "Frame", "Joint", "Robot", "Tool", "ToolType", "build_design", "load_design", "schema"]
