// placeholder, filled in by the task planner work
