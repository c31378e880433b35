/*---------------------------------------------------------------------------*\
    powderbench: the granular-temperature part of the particle-pressure
    gradient, which v1912's twoPhaseEulerFoam leaves out.

Class
    Foam::granularTemperaturePressure

Description
    With p_s = P(alpha) Theta + p_f(alpha), grad p_s = (dp_s/dalpha) grad alpha
    + P grad Theta; v1912 applies only the first part. This class adds
    -P grad Theta to the particle momentum equation as an explicit source,
    with the Lun P = rho alpha (1 + 2 (1 + e) alpha g0) (the model's e and
    gs0.<phase>; other granular pressure models are refused), computed on
    faces and reconstructed to the cells. Dilute guard: a face's force fades
    linearly to zero as the more dilute of its cells goes from alphaDense to
    alphaDense/2, and Theta = 0 in cells below alphaDense/2 after each
    kineticTheory correct. Without the dictionary or with thetaGradient off,
    the stock solver. Why the guard, and measurements: openfoam/README.md.
    Entries: thetaGradient on|off; particlePhase (the phase with the
    kineticTheory RAS model); alphaDense in (0, alphaMax) (default 0.1).

Usage
    constant/granularPressureGradient:
        thetaGradient   on;
        particlePhase   particles;
        alphaDense      0.1;        // optional

SourceFiles
    granularTemperaturePressure.C

\*---------------------------------------------------------------------------*/

#ifndef granularTemperaturePressure_H
#define granularTemperaturePressure_H

#include "fvCFD.H"
#include "twoPhaseSystem.H"

namespace Foam
{

class granularTemperaturePressure
{
    const fvMesh& mesh_;
    bool active_;
    word particlePhase_;
    scalar e_;
    scalar alphaDense_;

public:

    granularTemperaturePressure(const fvMesh& mesh, const twoPhaseSystem& fluid);

    bool active() const
    {
        return active_;
    }

    //- Add -P grad Theta (as eqn -= force) to the particle phase's equation
    void addSource(const phaseModel& phase, fvVectorMatrix& eqn) const;

    //- Theta = 0 where alpha < alphaDense/2, after each turbulence correct
    void clearDiluteTheta(const twoPhaseSystem& fluid) const;
};

} // End namespace Foam

#endif
