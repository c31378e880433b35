/*---------------------------------------------------------------------------*\
powderbench overlay file (NOT in stock OpenFOAM v1912).

Class
    Foam::gravityMotion

Description
    Optional time-varying gravity for twoPhaseEulerFoam, from
    constant/gravityMotion (absent: constant g, the stock solver). update(),
    after each ++runTime, sets g(t) and recomputes gh, ghf and
    p_rgh = p - rho gh (p continuous). g0 is constant/g.
    type sinusoidal (paper Eq 31, with a w^2 divided by |g0|):
        g(t) = g0 (1 - (a w^2/|g0|) sin(w t)),  w = 2 pi f;
        frequency f [Hz] >= 0; amplitude a [m] >= 0.
    type precessing (paper Eq 34-37, cone of half-angle theta about n):
        g(t) = |g0| (-cos(theta) n + sin(theta)(cos(w t) e1 + sin(w t) e2)),
        e1 = referenceDirection minus its n part, e2 = n x e1;
        halfAngle theta [deg] in [0, 90); omega w [rad/s] >= 0;
        axis n, "up" (default (0 1 0)); referenceDirection, g's horizontal
        direction at t = 0 (default (0 0 1), or (1 0 0) if axis is along z);
        centrifugal on|off (default on): paper Eq 38 on the particle momentum,
        alpha rho (-(W x (W x (r - origin)))), W = w rotationAxis;
        particlePhase <name>; origin [m]; rotationAxis (default axis);
        writeCentrifugalSource on|off (default off): writes
        centrifugalSource.<particlePhase> [kg/m^2/s^2].
    type program (a part's shake-and-tilt program, powderbench/part/program.py):
        steps ( { duration [s] > 0; direction (gravity's direction, any length);
                  halfAngle [deg] in [0, 90) (default 0); omega [rad/s] >= 0
                  (default 0); referenceDirection (as precessing) } ... );
        step k holds from the sum of the earlier durations; within it g is
        |g0| direction (halfAngle 0) or the precessing cone about
        axis = -direction with the step's own time t - t_k; after the last
        step the last holds. centrifugal, particlePhase, origin as
        precessing, with W = omega_k axis_k of the step in force.
    Details: openfoam/README.md.

Usage
    constant/gravityMotion:
        type        precessing;
        halfAngle   10;
        omega       6.283;
        particlePhase particles;
        origin      (0 0 0);

SourceFiles
    gravityMotion.C

\*---------------------------------------------------------------------------*/

#ifndef gravityMotion_H
#define gravityMotion_H

#include "fvCFD.H"
#include "uniformDimensionedFields.H"
#include "twoPhaseSystem.H"

namespace Foam
{

class gravityMotion
{
public:

    enum class motionType { none, sinusoidal, precessing, program };

    //- One step of a program: [start, end) with its own cone
    struct programStep
    {
        scalar start, end;
        vector axis, e1, e2;    // unit; axis = -direction
        scalar halfAngle;       // [rad]
        scalar omega;           // [rad/s]
    };

private:

    const fvMesh& mesh_;
    const twoPhaseSystem& fluid_;
    const uniformDimensionedScalarField& hRef_;
    volScalarField& gh_;
    surfaceScalarField& ghf_;
    const volScalarField& p_;
    volScalarField& p_rgh_;

    //- The registered g object (meshObjects::gravity) that the solver,
    //  twoPhaseSystem (by reference) and the prgh* boundary conditions read
    uniformDimensionedVectorField& g_;

    //- constant/g as read at start-up
    const vector g0_;

    motionType type_;

    // sinusoidal
    scalar frequency_;
    scalar amplitude_;

    // precessing
    scalar halfAngle_;      // [rad]
    scalar omega_;          // [rad/s]
    vector axis_;           // unit, "up"
    vector e1_, e2_;        // unit, horizontal; g's horizontal part at t = 0 is e1
    bool centrifugal_;
    word particlePhase_;
    vector rotationAxis_;   // unit
    point origin_;
    autoPtr<volVectorField> centrifugalSourcePtr_;

    // program
    List<programStep> steps_;

    void read(const dictionary& dict);

    //- The steps of type program
    void readProgram(const dictionary& dict);

    //- particlePhase, origin, writeCentrifugalSource (precessing, program)
    void readCentrifugal(const dictionary& dict);

    //- The program step in force at t (the last after the program ends)
    const programStep& stepAt(const scalar t) const;

    //- e1, e2 of a cone about unit axis n from a reference direction
    static void coneBasis
    (
        const dictionary& dict,
        const vector& n,
        vector& e1,
        vector& e2
    );

    static vector unitVector
    (
        const dictionary& dict,
        const word& keyword,
        const vector& deflt
    );

public:

    gravityMotion
    (
        const fvMesh& mesh,
        const twoPhaseSystem& fluid,
        const uniformDimensionedScalarField& hRef,
        volScalarField& gh,
        surfaceScalarField& ghf,
        const volScalarField& p,
        volScalarField& p_rgh
    );

    bool active() const { return type_ != motionType::none; }

    //- Gravity vector of the selected model at time t
    vector gAt(const scalar t) const;

    //- Set g to g(current time), recompute gh, ghf, p_rgh; print g.
    //  No-op when inactive.
    void update();

    //- Centrifugal acceleration -(W x (W x (r - origin))) at the cell centres,
    //  W = omega axis of the current time (of the step in force: program)
    tmp<volVectorField> centrifugalAcceleration() const;

    //- Subtract the centrifugal source alpha*rho*a_cf of Eq 38 from eqn
    //  (eqn is "LHS - RHS" in pU/UEqns.H and pUf/UEqns.H, so -= adds it
    //  to the right-hand side) if phase is the particle phase and the term
    //  is on.  No-op otherwise.
    void addCentrifugalSource(const phaseModel& phase, fvVectorMatrix& eqn);
};

} // End namespace Foam

#endif
