"""Engine controls: fuel control / EEC schedules and limiters."""
