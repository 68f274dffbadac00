# Host-only tests: they compare the runtime against KDL, FCL and OMPL, or drive the CLI.
