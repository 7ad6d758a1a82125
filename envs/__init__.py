"""TorchRL environments built on hal.Robot."""
