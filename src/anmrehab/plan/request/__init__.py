"""What a plan is asked for: its settings and the safety limits it must keep."""
