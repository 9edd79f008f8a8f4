"""Transfer-function engine models (AIR4548B 4.5) and their generator."""
