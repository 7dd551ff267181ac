# The fit library arrives with the fit issue.
