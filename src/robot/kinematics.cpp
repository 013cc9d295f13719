// Placeholder: the robot and scene modules are being implemented (issue 4).
