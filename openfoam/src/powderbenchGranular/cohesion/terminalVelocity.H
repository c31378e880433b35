/*---------------------------------------------------------------------------*\
    powderbench: terminal settling velocity of one sphere (paper Eq 27).

Description
        u_t = sqrt((4/3) ((rho_s - rho_g)/rho_g) d g / C_d)          (Eq 27)
    with C_d of Eq 14 (Schiller-Naumann, 0.44 above Re = 1000) at the
    terminal Reynolds number rho_g d u_t/mu_g itself, solved by Newton's
    method in Re; single particle, no voidage factor. SI inputs; d, mu_g,
    g > 0 and rho_s > rho_g > 0, else FatalError. Derivation:
    openfoam/README.md.

Usage
    powderbench::terminalVelocity(d, rhoS, rhoG, muG, mag(g))

SourceFiles
    terminalVelocity.C

\*---------------------------------------------------------------------------*/

#ifndef powderbenchTerminalVelocity_H
#define powderbenchTerminalVelocity_H

#include "volFields.H"

namespace Foam
{
namespace powderbench
{

//- Terminal velocity [m/s] of one sphere; SI inputs (FatalError outside
//  the range above)
scalar terminalVelocity
(
    const scalar d,
    const scalar rhoS,
    const scalar rhoG,
    const scalar muG,
    const scalar g
);

//- Cell- and face-wise terminal velocity field [m/s]
tmp<volScalarField> terminalVelocity
(
    const volScalarField& d,
    const volScalarField& rhoS,
    const volScalarField& rhoG,
    const volScalarField& muG,
    const scalar g
);

} // End namespace powderbench
} // End namespace Foam

#endif
