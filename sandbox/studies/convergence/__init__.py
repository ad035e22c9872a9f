"""`sandbox convergence`: does the simulator give the answer of a fine step, and MuJoCo's?

A fixed reference set of motions (standing, the drop, motors off, the sine trot, the shipped
champion and the best members of paper-setting runs) is simulated at every physics step of a list,
in the sandbox and in MuJoCo (at two solver settings and two touch sensors), and each motion is
measured the same way in both engines (`measure`). The study is resumable: each (engine, step) cell
is one file, and the reference runs are stored genomes.

    config.py     the study's settings (ConvergenceConfig, TINY)
    reference.py  the reference set: fixed motions, evolved runs, stored genomes
    measure.py    distances, torso height, slip of loaded feet, weight on the feet, from a trajectory
    cells.py      one cell: every motion at one step in one engine
    study.py      the resumable driver
    report.py     the table, the targets and the plot
"""
