# the costate command
