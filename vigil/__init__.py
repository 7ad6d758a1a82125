"""vigil: vision-grounded task execution and monitoring for mobile manipulators."""

__version__ = "0.1.0"
