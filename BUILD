# ctxrl root package. Code lives in base/, tensor/, autodiff/, nn/, rl/, contextual/,
# envs/, eval/ and tests/ (see README.md).
