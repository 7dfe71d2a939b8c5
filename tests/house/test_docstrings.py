"""Every public module, class, function and method of the package has a docstring."""

import importlib
import inspect
import pkgutil

import autopilot


def _public_objects():
    for info in pkgutil.walk_packages(autopilot.__path__, "autopilot."):
        mod = importlib.import_module(info.name)
        yield info.name, mod
        for name, obj in vars(mod).items():
            if name.startswith("_") or getattr(obj, "__module__", None) != mod.__name__:
                continue
            if inspect.isfunction(obj) or inspect.isclass(obj):
                yield f"{info.name}.{name}", obj
                if inspect.isclass(obj):
                    for mname, meth in vars(obj).items():
                        if not mname.startswith("_") and inspect.isfunction(meth):
                            yield f"{info.name}.{name}.{mname}", meth


def test_every_public_object_is_documented():
    missing = [name for name, obj in _public_objects() if not (obj.__doc__ or "").strip()]
    assert not missing, missing


def test_the_public_api_documents_its_parameters():
    """The entry points users call take numpydoc Parameters/Returns sections."""
    from autopilot.control.mpc import INLMPC
    from autopilot.model import AircraftModel
    from autopilot.plant import JSBSimPlant

    for fn in (INLMPC.step, AircraftModel.f, AircraftModel.jacobians, JSBSimPlant.reset,
               JSBSimPlant.apply):
        doc = inspect.getdoc(fn)
        assert "Parameters\n----------" in doc and "Returns\n-------" in doc, fn.__qualname__
