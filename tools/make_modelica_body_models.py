"""Write models/CoulombFMU/BodyModels/ (package.mo, package.order) from the body-model library.

    python tools/make_modelica_body_models.py

Run it after adding or changing a body model in python/coulombfmu/data/bodies/ (a test fails until then).
"""

from coulombfmu.packaging.modelica import BODY_MODELS_FILE, body_models_order, body_models_package

if __name__ == "__main__":
    BODY_MODELS_FILE.parent.mkdir(parents=True, exist_ok=True)
    BODY_MODELS_FILE.write_text(body_models_package())
    (BODY_MODELS_FILE.parent / "package.order").write_text(body_models_order())
    print(f"wrote {BODY_MODELS_FILE}")
