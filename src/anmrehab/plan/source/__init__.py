"""Where a plan starts and ends: the patient's and the healthy recordings, and the match."""
