# The vision library arrives with the vision issue.
