# Compiled parts; each adds one exported target.
