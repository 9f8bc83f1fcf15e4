"""The operability study behind ``ocp operability``: the grid of cases, where they run, the
limiting Hs of each column, the store that resumes, the table, the workability on a scatter
diagram and the figures. A front end: it dispatches to the devices, which never import it."""
