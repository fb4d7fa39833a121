"""Statistics of the discharges (``statistics``) and the fits (``fits``)."""
