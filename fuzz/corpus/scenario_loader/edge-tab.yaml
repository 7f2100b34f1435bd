robot:
	type: planar3r_lumped
