"""``python -m anmrehab.cli``."""

from anmrehab.cli import main

main()
