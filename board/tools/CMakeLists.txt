# host tools
