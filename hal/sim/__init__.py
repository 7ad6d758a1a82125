"""SAPIEN backend. Importing this package does not import SAPIEN; `robot` and `world` do."""
