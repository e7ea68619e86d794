"""cablebot: closed-loop optimal sliding-mode simulation and DLCC search for cable-suspended robots."""

__version__ = "0.1.0"
