"""Configuration: each room's settings dataclass mirrored as a Hydra structured config
(`schema`), and the composed config turned into validated room settings (`parse`)."""
