"""hpmodel: verified models of roll-coupled hydro-pneumatic suspensions.

Implements the models of N. Sundaresan, *A study of negative feedback damping
property of roll-coupled hydro-pneumatic suspensions*, MASc thesis, Concordia
University, 2018, in two forms: ``derived`` (from the stated assumptions, the
default) and ``published`` (the printed equations). Modules, by layer (docs/architecture.md):

the circuit and its parameters
  ``circuit``     circuits as data: the file format, its checks, the presets (``hpmodel/circuits/*.toml``)
  ``configs``     the shipped circuits by name, a user's circuit from its file
  ``params``      parameters (Tables 3.1, 3.2), TOML overrides, validation and cross-checks
  ``inputs``      what enters: arguments, typed numbers, CSV and TOML files, checked at the boundary
  ``model``, ``stamp``   the generated CasADi functions (the package's and a user's circuit's), their stamps
the physics at run time
  ``statics``, ``damping``, ``valves``, ``cavitation``   static properties, force-velocity, valves, the floor
  ``suspension``, ``vehicle``, ``analysis``   the circuit's fluid model, the roll-plane vehicle, equilibrium
                  and linearisation
  ``excitation``, ``simulation``, ``signals``, ``validity``, ``periodic``, ``transmissibility``   time domain
  ``metrics``, ``ride``, ``design``, ``fitting``, ``cluster``   ride metrics, design by Ipopt, fits, sweeps
  ``export``, ``schematic``, ``files``, ``console``   FMU and C, circuit drawings, output files, the terminal
the thesis and the command
  ``thesis``      the thesis' values, readings, identifications, errata and the reproduction
  ``cli``         the ``hpmodel`` command
"""

__version__ = "0.1.0"
