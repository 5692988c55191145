/**
 * diffkin: forward kinematics and the space, body and hybrid geometric Jacobians of serial
 * manipulators. Conventions (twist order, frames, DH, PoE, model files, error codes) are
 * defined once, in spec/CONVENTIONS.md of the repository; the declarations here cite its
 * sections rather than restate them.
 *
 * <p>Start with {@link io.github.diffkin.ModelLoader} (model files, URDFs, built-in models by
 * name, export) or the factories of {@link io.github.diffkin.Robot}, and evaluate with a
 * per-thread {@link io.github.diffkin.Workspace}. Every array is a plain {@code double[]}, row-major,
 * written into a caller-provided output: no dependency in the hot path, no garbage per call,
 * and trivially wrapped by matrix libraries (EJML's {@code DMatrixRMaj.wrap(6, n, J)}).
 */
package io.github.diffkin;
