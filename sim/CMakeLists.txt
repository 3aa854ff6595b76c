# texgrid::sim — see design.md for what this module holds and may use.
# (sources are added as the module's issue lands)
